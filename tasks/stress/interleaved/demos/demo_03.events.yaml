events:
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 2.0}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 2.55}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 4.85}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 5.35}
