events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 2.3}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 4.633333}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 5.0}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 7.566667}
