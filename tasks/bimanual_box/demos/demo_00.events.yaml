events:
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 4.3}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 7.2}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 12.5}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 13.05}
