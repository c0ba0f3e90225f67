events:
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 1.95}
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 2.1}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 4.5}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 4.6}
