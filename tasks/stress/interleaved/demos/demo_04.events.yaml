events:
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 1.85}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 2.4}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 5.15}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 6.55}
