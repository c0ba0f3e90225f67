events:
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 2.133333}
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 2.233333}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 5.1}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 5.4}
