events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 1.9}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 7.466667}
