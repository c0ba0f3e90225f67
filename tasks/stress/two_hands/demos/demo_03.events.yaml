events:
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 1.9}
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 3.35}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 4.95}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 6.15}
