events:
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 1.7}
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 3.5}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 3.9}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 5.9}
