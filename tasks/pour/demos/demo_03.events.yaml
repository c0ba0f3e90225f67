events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 4.4}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 16.3}
