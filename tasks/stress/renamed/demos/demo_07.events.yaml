events:
  - {"type": "add", "objects": ["cup_1"], "to": "right_hand", "t": 1.85}
  - {"type": "add", "objects": ["cup_1"], "to": "world", "t": 4.65}
  - {"type": "add", "objects": ["obj_0f7dd5"], "to": "right_hand", "t": 6.95}
  - {"type": "add", "objects": ["obj_0f7dd5"], "to": "world", "t": 9.95}
