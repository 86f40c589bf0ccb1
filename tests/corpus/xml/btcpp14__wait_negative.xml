<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Insert">
      <Wait duration_s="-5"/>
    </Sequence>
  </BehaviorTree>
</root>
