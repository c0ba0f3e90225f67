events:
  - {"type": "add", "objects": ["cup_1"], "to": "right_hand", "t": 1.75}
  - {"type": "add", "objects": ["cup_1"], "to": "world", "t": 4.75}
  - {"type": "add", "objects": ["obj_3909e7"], "to": "right_hand", "t": 6.85}
  - {"type": "add", "objects": ["obj_3909e7"], "to": "world", "t": 9.7}
