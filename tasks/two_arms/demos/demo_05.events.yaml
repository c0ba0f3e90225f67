events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.8}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.55}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 13.15}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 18.05}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 21.75}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 25.9}
