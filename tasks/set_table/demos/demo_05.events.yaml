events:
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 4.65}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 9.35}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 13.55}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 19.0}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 23.9}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 28.35}
