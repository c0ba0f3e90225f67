events:
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 2.066667}
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 3.766667}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 4.966667}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 6.8}
