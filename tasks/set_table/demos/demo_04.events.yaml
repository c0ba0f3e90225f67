events:
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 4.1}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 9.2}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 13.3}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 18.15}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 22.0}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 26.2}
