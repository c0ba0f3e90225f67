events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.75}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.05}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 13.35}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 17.8}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 22.2}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 26.15}
