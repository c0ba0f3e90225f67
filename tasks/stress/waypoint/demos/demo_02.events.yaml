events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 1.933333}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 7.266667}
