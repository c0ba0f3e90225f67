events:
  - {"type": "add", "objects": ["cup_1"], "to": "right_hand", "t": 2.0}
  - {"type": "add", "objects": ["cup_1"], "to": "world", "t": 4.233333}
  - {"type": "add", "objects": ["obj_33e1c8"], "to": "right_hand", "t": 6.066667}
  - {"type": "add", "objects": ["obj_33e1c8"], "to": "world", "t": 8.583333}
