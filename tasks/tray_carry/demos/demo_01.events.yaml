events:
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 3.9}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 9.15}
