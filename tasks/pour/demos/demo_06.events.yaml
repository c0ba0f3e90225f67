events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 4.85}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 16.55}
