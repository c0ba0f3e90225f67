events:
  - {"type": "add", "objects": ["green_block"], "to": "right_hand", "t": 4.55}
  - {"type": "add", "objects": ["green_block"], "to": "world", "t": 10.25}
  - {"type": "add", "objects": ["blue_block"], "to": "right_hand", "t": 13.4}
  - {"type": "add", "objects": ["blue_block"], "to": "world", "t": 17.95}
