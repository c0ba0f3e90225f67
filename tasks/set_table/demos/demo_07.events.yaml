events:
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 3.35}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 9.1}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 13.2}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 18.7}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 22.9}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 26.5}
