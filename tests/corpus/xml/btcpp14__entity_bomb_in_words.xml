<?xml version="1.0"?>
<!DOCTYPE root [
<!ENTITY a "aaaa">
<!ENTITY b "&a;&a;">
]>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <Contribute motion="align"/>
    </Sequence>
  </BehaviorTree>
</root>
