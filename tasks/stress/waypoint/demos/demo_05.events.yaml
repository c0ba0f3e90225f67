events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 2.15}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 8.2}
