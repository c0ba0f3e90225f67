events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.6}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.0}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 10.45}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 15.65}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 19.0}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 22.7}
