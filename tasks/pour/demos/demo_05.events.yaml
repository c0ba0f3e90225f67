events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 3.65}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 16.55}
