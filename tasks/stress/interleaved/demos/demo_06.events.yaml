events:
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 1.633333}
  - {"type": "add", "objects": ["fork"], "to": "left_hand", "t": 2.733333}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 4.6}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 5.966667}
