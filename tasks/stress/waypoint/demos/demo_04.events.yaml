events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 1.966667}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 8.3}
