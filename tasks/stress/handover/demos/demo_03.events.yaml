events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 1.85}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 3.9}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 4.2}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 6.266667}
