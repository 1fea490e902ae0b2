# expect: 
# nothing here
