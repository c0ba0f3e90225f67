events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 3.6}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 15.85}
