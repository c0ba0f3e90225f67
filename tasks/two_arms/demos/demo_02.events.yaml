events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.35}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.65}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 13.55}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 17.7}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 21.85}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 26.5}
