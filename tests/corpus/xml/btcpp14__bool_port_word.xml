<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <Contribute motion="a" finish="yes please"/>
    </Sequence>
  </BehaviorTree>
</root>
