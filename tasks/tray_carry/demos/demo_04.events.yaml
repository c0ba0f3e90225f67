events:
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 4.7}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 10.3}
