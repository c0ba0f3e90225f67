events:
  - {"type": "add", "objects": ["cup_1"], "to": "right_hand", "t": 2.0}
  - {"type": "add", "objects": ["cup_1"], "to": "world", "t": 4.966667}
  - {"type": "add", "objects": ["obj_fd9ff3"], "to": "right_hand", "t": 6.933333}
  - {"type": "add", "objects": ["obj_fd9ff3"], "to": "world", "t": 9.8}
