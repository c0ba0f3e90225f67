events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 4.05}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 17.0}
