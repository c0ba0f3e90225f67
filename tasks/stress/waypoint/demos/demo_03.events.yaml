events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 1.65}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 7.633333}
