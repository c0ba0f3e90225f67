events:
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 4.25}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 7.25}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 12.15}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 12.75}
