viewer: false
first: 5
