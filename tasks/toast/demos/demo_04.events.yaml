events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.65}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.75}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.45}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 16.35}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 19.5}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 23.65}
