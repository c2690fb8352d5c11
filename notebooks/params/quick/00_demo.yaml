viewer: false
first: 10
