events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 3.7}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 15.3}
