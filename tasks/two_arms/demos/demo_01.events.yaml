events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 8.7}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 12.35}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 16.2}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 20.55}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 28.2}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 32.1}
