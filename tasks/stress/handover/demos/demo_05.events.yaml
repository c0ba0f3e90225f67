events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 1.566667}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 3.666667}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 4.133333}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 6.466667}
