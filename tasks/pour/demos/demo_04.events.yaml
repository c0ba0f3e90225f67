events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 3.35}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 14.9}
