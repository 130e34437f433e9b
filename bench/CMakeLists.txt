# bench: pending
