events:
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 3.7}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 8.5}
  - {"type": "add", "objects": ["toast"], "to": "right_hand", "t": 11.5}
  - {"type": "add", "objects": ["toast"], "to": "world", "t": 17.4}
  - {"type": "add", "objects": ["plate", "toast"], "to": "right_hand", "t": 20.3}
  - {"type": "add", "objects": ["plate", "toast"], "to": "world", "t": 25.1}
