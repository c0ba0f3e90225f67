events:
  - {"type": "add", "objects": ["cup_2"], "to": "right_hand", "t": 2.1}
  - {"type": "add", "objects": ["cup_2"], "to": "world", "t": 4.85}
  - {"type": "add", "objects": ["obj_b194b5"], "to": "right_hand", "t": 6.65}
  - {"type": "add", "objects": ["obj_b194b5"], "to": "world", "t": 9.3}
