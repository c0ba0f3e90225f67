events:
  - {"type": "add", "objects": ["cup_1"], "to": "right_hand", "t": 1.8}
  - {"type": "add", "objects": ["cup_1"], "to": "world", "t": 4.3}
  - {"type": "add", "objects": ["obj_76f6b0"], "to": "right_hand", "t": 6.016667}
  - {"type": "add", "objects": ["obj_76f6b0"], "to": "world", "t": 8.483333}
