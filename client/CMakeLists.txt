# client: pending
