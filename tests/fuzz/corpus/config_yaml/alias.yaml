a: &a [1,2,3]
b: [*a, *a, *a]
rate_hz: 5
