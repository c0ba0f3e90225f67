events:
  - {"type": "add", "objects": ["cup_3"], "to": "right_hand", "t": 1.8}
  - {"type": "add", "objects": ["cup_3"], "to": "world", "t": 4.633333}
  - {"type": "add", "objects": ["obj_7a3630"], "to": "right_hand", "t": 6.8}
  - {"type": "add", "objects": ["obj_7a3630"], "to": "world", "t": 9.466667}
