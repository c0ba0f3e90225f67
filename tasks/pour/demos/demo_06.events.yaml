events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 4.9}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 17.25}
