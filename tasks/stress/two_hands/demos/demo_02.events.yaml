events:
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 1.8}
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 3.566667}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 4.4}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 5.866667}
