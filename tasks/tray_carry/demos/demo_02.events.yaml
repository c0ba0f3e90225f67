events:
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 4.1}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 8.6}
