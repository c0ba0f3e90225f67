events:
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 2.25}
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 2.3}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 4.6}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 4.733333}
