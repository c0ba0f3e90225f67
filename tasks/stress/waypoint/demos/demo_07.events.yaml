events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 1.5}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 6.9}
