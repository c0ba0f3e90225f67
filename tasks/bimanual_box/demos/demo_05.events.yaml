events:
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 4.8}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 8.25}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 13.4}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 13.9}
