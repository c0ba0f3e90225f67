events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 4.55}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.85}
  - {"type": "add", "objects": ["red_block"], "to": "right_hand", "t": 13.15}
  - {"type": "add", "objects": ["red_block"], "to": "world", "t": 17.6}
  - {"type": "add", "objects": ["green_block"], "to": "left_hand", "t": 21.95}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 25.95}
