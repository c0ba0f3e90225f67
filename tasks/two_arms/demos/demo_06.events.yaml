events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.75}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 10.95}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 15.0}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 19.65}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 24.15}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 29.15}
