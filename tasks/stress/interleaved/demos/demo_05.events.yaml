events:
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 1.883333}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 4.4}
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 4.866667}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 8.066667}
