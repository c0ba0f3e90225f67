events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 1.666667}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 7.333333}
