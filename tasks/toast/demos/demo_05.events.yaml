events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.65}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.05}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 10.5}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 15.7}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 18.85}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 22.6}
