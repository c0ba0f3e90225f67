events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.15}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 8.95}
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 13.7}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 19.65}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 22.6}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 26.75}
