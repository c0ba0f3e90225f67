events:
  - {"type": "add", "objects": ["cup_3"], "to": "right_hand", "t": 1.9}
  - {"type": "add", "objects": ["cup_3"], "to": "world", "t": 4.5}
  - {"type": "add", "objects": ["obj_5df6b6"], "to": "right_hand", "t": 6.266667}
  - {"type": "add", "objects": ["obj_5df6b6"], "to": "world", "t": 8.733333}
