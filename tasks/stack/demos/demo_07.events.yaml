events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.3}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.2}
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 13.4}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 18.3}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 21.85}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 27.6}
