events:
  - {"type": "add", "objects": ["cup"], "to": "left_hand", "t": 2.016667}
  - {"type": "add", "objects": ["bowl"], "to": "right_hand", "t": 2.116667}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 4.516667}
  - {"type": "add", "objects": ["bowl"], "to": "world", "t": 4.75}
