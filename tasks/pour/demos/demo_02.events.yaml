events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 4.75}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 15.7}
