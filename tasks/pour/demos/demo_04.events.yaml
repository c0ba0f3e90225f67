events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 3.3}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 14.25}
