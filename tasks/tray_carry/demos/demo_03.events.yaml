events:
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 4.5}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 10.5}
