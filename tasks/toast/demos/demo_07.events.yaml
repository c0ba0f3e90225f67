events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.6}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.3}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.05}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 16.65}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 19.2}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 24.15}
