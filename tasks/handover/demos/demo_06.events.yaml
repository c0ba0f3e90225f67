events:
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 3.2}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 9.6}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 10.3}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 19.8}
